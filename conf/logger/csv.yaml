# Metrics as CSV under the run's output folder (csv/version_N/metrics.csv).
_target_: lightning.pytorch.loggers.CSVLogger
name: csv
