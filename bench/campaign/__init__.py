"""Test campaigns: many ordinary runs across parameters, drivers and faults, on Dask distributed."""
