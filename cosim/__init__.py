"""ligafab.cosim"""
