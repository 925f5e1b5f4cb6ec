"""What a run's records add up to: tables, metrics with intervals, reports, sweeps, plots,
the paper's rows and W&B tracking."""
