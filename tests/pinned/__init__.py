"""Pinned summary figures of the shipped runs (see ``make_pinned.py``)."""
