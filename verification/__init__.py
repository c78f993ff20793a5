"""The verification harness: scenes, exact solutions, metrics, the `sphv` command, bench and report."""
