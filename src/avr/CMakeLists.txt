# The ATmega timers as cycle-level models: the pins the chip draws from their
# register writes.
servoscope_stage(avr SOURCES timer.cpp timer_pin.cpp LINKS servoscope_base)
