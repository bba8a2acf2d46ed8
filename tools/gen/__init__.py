"""Generators of committed data (the arrangements under data/arrangements/)."""
