"""ligafab.fmus"""
