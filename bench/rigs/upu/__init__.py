"""The 4-UPU's rig folder: the pouring mechanism with its ladle (rig.py, run.py, plan.py), the
ladle's liquid and slosh figures, the recording, outputs and plots, the singular-set maps and the
mechanism's demo recording."""
