<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="servoscope" tests="5" failures="0" errors="0">
  <testsuite name="sweep.vcd" tests="5" failures="0" errors="0" skipped="0">
    <properties><property name="spec" value="hobby.toml"/><property name="signal" value="logic.OC1A"/><property name="pulses" value="170"/></properties>
    <testcase classname="sweep.vcd" name="signal" file="sweep.vcd"/>
    <testcase classname="sweep.vcd" name="pulse-width" file="sweep.vcd"/>
    <testcase classname="sweep.vcd" name="period" file="sweep.vcd"/>
    <testcase classname="sweep.vcd" name="frame-gap" file="sweep.vcd"/>
    <testcase classname="sweep.vcd" name="end-dwell" file="sweep.vcd"/>
  </testsuite>
</testsuites>
