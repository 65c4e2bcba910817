"""fem: see the README (work in progress)."""
