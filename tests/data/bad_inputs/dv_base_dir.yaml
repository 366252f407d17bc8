base: csv
