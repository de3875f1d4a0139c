# GitLab CI: include this file from .gitlab-ci.yml (include: local: ci/gitlab-ci.yml).
# Installs servoscope, builds the firmware, runs it in simavr and checks its
# timing; GitLab shows the JUnit reports in the merge request's test tab and
# keys their history on classname and name, which servoscope keeps stable.
servo-timing:
  image: debian:12
  script:
    - scripts/bootstrap
    - cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSERVOSCOPE_TESTS=OFF
    - cmake --build build -j"$(nproc)"
    - cmake --install build --prefix /usr/local
    - ci/firmware-check build/ci
  artifacts:
    when: always
    paths:
      - build/ci/
    reports:
      junit: build/ci/*.xml
