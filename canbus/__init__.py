"""canbus"""
