"""ligafab.layout"""
