"""Oracle trajectories → down-sampled, K-window Swift examples."""
