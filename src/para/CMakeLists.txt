# The Para-analyzer of Paraconsistent Annotated Evidential Logic Eτ: distances
# to evidence (μ, λ), evidence to one of 12 states, in per-mille integers. Its
# C header is the firmware's too; the readers of sensor logs, the checks, the
# generator and the lattice plot all use it.
servoscope_stage(para SOURCES para.cpp LINKS servoscope_base)
