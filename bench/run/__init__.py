"""The run pipeline: scenario -> planner -> robot -> stream check -> driver -> world -> plant ->
outputs (`bench.run.pipeline.run_scenario`), its options and result, the cycle loop, and signal
handling."""
