current: 2.5
