<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="servoscope" tests="6" failures="0" errors="0">
  <testsuite name="sweep.vcd:logic.OC1A" tests="6" failures="0" errors="0" skipped="1">
    <properties><property name="spec" value="hobby.toml"/><property name="signal" value="logic.OC1A"/><property name="pulses" value="170"/></properties>
    <testcase classname="sweep.vcd:logic.OC1A" name="signal" file="sweep.vcd"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="pulse-width" file="sweep.vcd"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="period" file="sweep.vcd"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="frame-gap" file="sweep.vcd"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="end-dwell" file="sweep.vcd"/>
    <testcase classname="sweep.vcd:logic.OC1A" name="register-mismatch" file="sweep.vcd">
      <skipped message="not judged: OC1A is driven by Timer1, and the capture does not trace TCCR1A, TCCR1B: the pin cannot be rebuilt"/>
    </testcase>
  </testsuite>
</testsuites>
