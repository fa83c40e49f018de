"""ligafab.process: recipe and design loading (units via pint), traveler, plating, stress, rules."""
