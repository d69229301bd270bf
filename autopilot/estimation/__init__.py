"""Estimation (thesis §4.2-4.3): GPS filtering, local frame, extrapolation, lever arm, IMU filtering."""
