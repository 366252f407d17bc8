current: {csv: CSV_FILE, time_column: t_s, value_column: i_A}
#csv
t_s,i_A
0,0
1,2
2,-3
