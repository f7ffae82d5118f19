# Cyclone DDS (Debian: cyclonedds-dev, cyclonedds-tools). Included by every directory that links
# DDS targets, so the imported targets are visible there.
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
