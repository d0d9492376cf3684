# Walk # Walk +.0}ddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddd
commands:
  - # Wah+dddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddnds:
  - # Vahÿÿÿÿÿÿ®®®.