<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="servoscope" tests="6" failures="0" errors="0" time="T">
  <testsuite name="sweep.vcd:logic.OC1A" tests="6" failures="0" errors="0" skipped="1" time="T" timestamp="STAMP">
    <properties><property name="spec" value="hobby.toml"/><property name="signal" value="logic.OC1A"/><property name="pulses" value="170"/></properties>
    <testcase classname="sweep.vcd:logic.OC1A" name="signal" file="sweep.vcd" time="T"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="pulse-width" file="sweep.vcd" time="T"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="period" file="sweep.vcd" time="T"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="frame-gap" file="sweep.vcd" time="T"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="end-dwell" file="sweep.vcd" time="T"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="register-mismatch" file="sweep.vcd" time="T">
      <skipped message="not judged: OC1A is driven by Timer1, and the capture does not trace TCCR1A, TCCR1B: the pin cannot be rebuilt"/>
    </testcase>
    <system-out>sweep.vcd: PASS signal logic.OC1A, vcd
spec Generic hobby servo, 180° (hobby.toml)
width 170: min 999.940 µs mean 1.50017 ms max 2.00581 ms stddev 363.805 µs
period 170: min 19.99994 ms mean 20.00017 ms max 20.00581 ms stddev 983.361 ns
</system-out>
  </testsuite>
</testsuites>
