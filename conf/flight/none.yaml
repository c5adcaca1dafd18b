# No flight: the plan is judged as planned (the default).
name: none
enabled: false
