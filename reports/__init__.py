"""reports: see the README (work in progress)."""
