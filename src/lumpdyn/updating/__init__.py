"""Test planning (shaker points, sensor sets) and model updating against identified modes."""
