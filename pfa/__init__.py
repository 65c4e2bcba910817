"""pfa: see the README (work in progress)."""
