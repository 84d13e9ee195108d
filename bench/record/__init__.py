"""What a finished run writes: the rerun recording, CSV, plots and summary.json, per robot (one
interface, `bench.rigs.base.RunOutputs`), and the master-only outputs of a run against remote
drives."""
