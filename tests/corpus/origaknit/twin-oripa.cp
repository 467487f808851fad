# twin-oripa.cp: made for origaknit's test corpus (not written by ORIPA)
// ORIPA coordinates, y up; a valley runs across the upper half

1 -200.0 -200.0 200.0 -200.0
1	2.0E2	-2.0E2	200.0	2.0E2
1 200.0 200.0 -200.0 200.0
1 -200.0 200.0 -200.0 -200.0
2 -200.0 -200.0 200.0 200.0

3 -200.0 100.0 200.0 100.0
3 -100.0 -200.0 -100.0 200.0
0 100.0 -200.0 100.0 200.0
