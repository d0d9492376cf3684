commands:
  - {at_s: 0, [x]: 0}
