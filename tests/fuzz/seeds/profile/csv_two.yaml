current: {csv: CSV_FILE}
throttle:
  csv: CSV_FILE
#csv
time_s,current_A,throttle_pct
0,0,0
1,2,100
