"""afms steer: acoustic and magneto-acoustic steering (Sec 4.8)."""
