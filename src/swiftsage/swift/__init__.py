"""Swift, the fast policy: training (Lightning), export, and batched beam-search inference."""
