# Ground console (telemetry over DDS) lives here; see README "Folders".
