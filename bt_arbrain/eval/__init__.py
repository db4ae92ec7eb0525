"""Evaluation protocol, benchmarks and reports (may import everything, including sim)."""
