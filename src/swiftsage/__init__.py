"""swiftsage."""
