current: {time_s: [0, 0.1, 1], current_A: [0, 4, -4]}
throttle: {time_s: [0], throttle_pct: [50]}
