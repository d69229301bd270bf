"""gcs_bridge"""
