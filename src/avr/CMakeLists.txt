# The ATmega's Timer1 as a cycle-level model: the pin the chip draws from its
# register writes.
servoscope_stage(avr SOURCES timer1.cpp timer1_pin.cpp LINKS servoscope_base)
