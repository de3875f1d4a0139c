<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="servoscope" tests="5" failures="4" errors="0" time="T">
  <testsuite name="faults.vcd:bench.servo" tests="5" failures="4" errors="0" skipped="0" time="T" timestamp="STAMP">
    <properties><property name="spec" value="hobby.toml"/><property name="signal" value="bench.servo"/><property name="pulses" value="78"/></properties>
    <testcase classname="faults.vcd:bench.servo" name="signal" file="faults.vcd" time="T"/>
    <testcase classname="faults.vcd:bench.servo" name="pulse-width" file="faults.vcd" time="T">
      <failure type="pulse-width" message="1 violation; first: faults.vcd:49: violation: pulse-width 2.503 ms &gt; 2.020 ms at 0.201000 s">faults.vcd:49: violation: pulse-width 2.503 ms &gt; 2.020 ms at 0.201000 s
</failure>
    </testcase>
    <testcase classname="faults.vcd:bench.servo" name="period" file="faults.vcd" time="T">
      <failure type="period" message="1 violation; first: faults.vcd:53: violation: period 25.000 ms &gt; 22.000 ms at 0.221000 s">faults.vcd:53: violation: period 25.000 ms &gt; 22.000 ms at 0.221000 s
</failure>
    </testcase>
    <testcase classname="faults.vcd:bench.servo" name="frame-gap" file="faults.vcd" time="T">
      <failure type="frame-gap" message="1 violation; first: faults.vcd:57: violation: frame-gap 100.000 ms &gt; 60.000 ms at 0.246000 s">faults.vcd:57: violation: frame-gap 100.000 ms &gt; 60.000 ms at 0.246000 s
</failure>
    </testcase>
    <testcase classname="faults.vcd:bench.servo" name="end-dwell" file="faults.vcd" time="T">
      <failure type="end-dwell" message="1 violation; first: faults.vcd:61: violation: end-dwell 1.200 s &gt; 1.000 s at 0.346000 s">faults.vcd:61: violation: end-dwell 1.200 s &gt; 1.000 s at 0.346000 s
</failure>
    </testcase>
    <system-out>faults.vcd: FAIL signal bench.servo, vcd
spec Generic hobby servo, 180° (hobby.toml)
width 78: min 1.500 ms mean 1.897 ms max 2.503 ms stddev 217.300 µs
period 77: min 20.000 ms mean 21.104 ms max 100.000 ms stddev 9.068 ms
</system-out>
  </testsuite>
</testsuites>
