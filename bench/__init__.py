"""Benchmarks of sneps-uxo: ``python -m bench`` runs them all and prints their tables."""
