"""Reports: rich tables, plots, and files written whole or not at all."""
