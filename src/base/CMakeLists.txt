# Time in ticks and femtoseconds, exact decimals, durations and units, located
# input errors: what every stage speaks.
servoscope_stage(base SOURCES time.cpp diagnostic.cpp decimal.cpp units.cpp text.cpp huge_pages.cpp change_budget.cpp)
