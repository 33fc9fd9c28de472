"""Small shared report helpers for the checks (rich tables of pot listings)."""
from __future__ import annotations


def listing_table_rows(rows: list[dict], title: str):
    from ..tape.build import listing_table
    return listing_table(rows, title)
