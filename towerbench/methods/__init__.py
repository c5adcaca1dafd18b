"""Planning methods. Each follows ``towerbench.contract.Method``: validate, then plan, and never grades itself."""
