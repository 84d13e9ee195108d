"""Looking at runs afterwards: the real rerun viewer headless, the reviewer's checks, the report
table, the README's pictures."""
