"""The PPO baseline (paper Sec. IV-B)."""
