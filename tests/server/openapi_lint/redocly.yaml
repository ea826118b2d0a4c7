# The API document must pass Redocly's recommended rule set with zero errors (issue 13).
extends:
  - recommended
