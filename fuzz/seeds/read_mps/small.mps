NAME small
OBJSENSE
    MAX
ROWS
 N obj
 L c1
 G c2
COLUMNS
    M1 'MARKER' 'INTORG'
    x obj 1 c1 1
    x c2 1
    M2 'MARKER' 'INTEND'
    y obj 2 c1 1
RHS
    rhs c1 4 c2 1
RANGES
    rng c1 2
BOUNDS
 UP bnd x 3
 LO bnd y -1
 UP bnd y 5
SOS
 S1 SOS s1 9
    s1 x 1
    s1 y 2
ENDATA
