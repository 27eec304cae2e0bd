# expect: network.condition: 'great' is not allowed
network:
  condition: great
