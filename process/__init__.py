"""ligafab.process"""
