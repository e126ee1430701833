"""Built-in simulator: quad dynamics, a simulated ArduCopter MAVLink endpoint, renderer, scenes and trials."""
