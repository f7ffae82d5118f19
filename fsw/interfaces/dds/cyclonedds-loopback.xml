<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration for a loopback-only host: every participant binds to the loopback
     interface and traffic never leaves the machine (multicast TTL 0, no routing).
     Discovery (SPDP) goes by multicast on lo, data by unicast; participants take ports of their
     own (ParticipantIndex none), so the domain has no participant cap: unicast discovery with
     automatic participant indices (the earlier configuration) refused the 22nd participant of the
     host ("Failed to find a free participant index"), which let idle foreign participants lock
     the flight software out of its ground link.
     lo must have the MULTICAST flag and a multicast route, as the project's network namespaces
     set up (tests/ground/run_in_netns.sh, tests/sil/sil_run.sh):
       ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo
     Select it with  CYCLONEDDS_URI=file://<repo>/fsw/interfaces/dds/cyclonedds-loopback.xml
     (see docs/ground.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true" />
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
      <MulticastTimeToLive>0</MulticastTimeToLive>
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>none</ParticipantIndex>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
