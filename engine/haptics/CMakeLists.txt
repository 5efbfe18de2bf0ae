# The haptic device layer: devices (simulated, OpenHaptics via dlopen, USB
# probe), Safety, passivity control and the 1 kHz servo loop.
target_sources(heritage_engine PRIVATE
  device_limits.cpp
  simulated_touch.cpp
  touch_substeps.cpp
  safety.cpp
  passivity.cpp
  servo_loop.cpp
  wall_experiment.cpp
  openhaptics_device.cpp
  usb_probe.cpp
)
