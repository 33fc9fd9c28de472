"""Checks: the digital (scipy) reference simulation, the static check and the dynamic check."""
