# GitHub Actions: copy to .github/workflows/servoscope.yml. Installs
# servoscope, builds the firmware, runs it in simavr and checks its timing:
# violations become annotations on the capture's lines, the verdict table
# goes to the job summary, the JUnit reports are kept as an artifact.
name: servo timing
on: [push, pull_request]
jobs:
  servoscope:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - name: install servoscope
        run: |
          scripts/bootstrap
          cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSERVOSCOPE_TESTS=OFF
          cmake --build build -j"$(nproc)"
          cmake --install build --prefix /usr/local
      - name: firmware in simavr, checked by servoscope
        run: ci/firmware-check build/ci
      - name: keep the reports
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: servoscope-reports
          path: build/ci/*.xml
