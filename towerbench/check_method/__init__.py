"""``python -m towerbench.check_method method=NAME [overrides]``: the conformance check (towerbench.harness.conformance)."""
