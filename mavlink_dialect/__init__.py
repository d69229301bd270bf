"""mavlink_dialect"""
