//! Sans-IO simulation and autonomy models: world, aircraft, autopilot, sensors, planner, recovery.
