"""The built-in sample database: procedural faces for the demo and tests without ../shared."""
