# Flat ground only: the scene of the thesis' CSA_Walk / CSA_Trot knowledge bases (4.4.2, 7.1).
length: 10
scenarios:
  - {kind: flat}
