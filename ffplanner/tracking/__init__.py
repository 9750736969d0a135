"""Closed-loop execution of plans under model error (filled in below)."""
