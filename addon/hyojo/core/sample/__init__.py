"""Sample databases drawn from the built-in face pack: people, their expressions, simulated range scans."""
