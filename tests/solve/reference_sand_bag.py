# Independent reference for tests/solve/sand_bag.rs (the hand-written system) and
# tests/drop_test.rs (models/drop_test.stow compiled): the docs/physics.md §6 sand bag dropped
# from 50 mm, integrated with a fixed-step classical RK4 (h = 2 µs) and bisection on the
# guard, in plain Python (no solver code shared with the crate). Run:
#     python3 tests/solve/reference_sand_bag.py      (about 20 s)
# Output: events [0.1009637554692949, 0.22036012418842238,
# 0.31150145353147124, 0.44582465764986073, 0.45519773147906184]
# {1.5: 919.1155399959531, 3.0: 905.4864971190633, 5.0: 906.4391809969624}
# then one line per event: time s, kind, the lower particle's velocity before and after m/s,
# the impulse m_l |v+ - v-| N*s, and the lower particle's acceleration just before m/s^2:
# event 0.1009637554692949 touchdown -0.9904544411530997 -0.9537709433326146 1.3352793206656568 -9.81
# event 0.22036012418842238 lift_off 0.16831606630727414 0.16831606630727414 0.0 6.040056402408158
# event 0.31150145353147124 touchdown -0.6588023612204627 -0.634402273767853 0.8881631832749926 -10.020733811688794
# event 0.44582465764986073 lift_off 0.043162363438156603 0.043162363438156603 0.0 -10.021482115902392
# event 0.45519773147906184 touchdown -0.03955012356431087 -0.038085304173040097 0.053319425842256095 -7.727328831031516
mu, ml, k, c, kc, cc, ms, g = 54.6, 36.4, 75e3, 350.0, 531e3, 2000.0, 1.4, 9.81
def f(y, contact):
    qu, vu, ql, vl = y
    coup = k*(ql-qu) + c*(vl-vu)
    Fc = (-kc*ql + max(0.0, -cc*vl)) if contact else 0.0
    M = ml + ms if contact else ml
    return [vu, -g + coup/mu, vl, -g + (Fc - coup)/M]
def rk4(y, h, contact):
    k1 = f(y, contact)
    k2 = f([a+0.5*h*b for a,b in zip(y,k1)], contact)
    k3 = f([a+0.5*h*b for a,b in zip(y,k2)], contact)
    k4 = f([a+h*b for a,b in zip(y,k3)], contact)
    return [a + h/6*(p+2*q+2*r+s) for a,p,q,r,s in zip(y,k1,k2,k3,k4)]
y = [0.05,0.0,0.05,0.0]; t=0.0; contact=False; h=2e-6
out = {1.5: None, 3.0: None, 5.0: None}
events=[]
table=[]
while t < 5.0 - 1e-12:
    yn = rk4(y, h, contact)
    crossed = (not contact and y[2] >= 0 and yn[2] < 0) or (contact and y[2] <= 0 and yn[2] > 0)
    if crossed:
        lo, hi = 0.0, h
        for _ in range(60):
            mid = 0.5*(lo+hi); ym = rk4(y, mid, contact)
            if (not contact and ym[2] < 0) or (contact and ym[2] > 0): hi = mid
            else: lo = mid
        y = rk4(y, hi, contact); t += hi
        v_before, a_before = y[3], f(y, contact)[3]
        if not contact:
            y[3] *= ml/(ml+ms); contact = True
        else:
            contact = False
        events.append(t)
        table.append((t, "lift_off" if contact is False else "touchdown", v_before, y[3],
                      ml*abs(y[3] - v_before), a_before))
        continue
    y = yn; t += h
    for T in out:
        if out[T] is None and abs(t - T) < h/2:
            out[T] = (-kc*y[2] + max(0.0, -cc*y[3])) if contact else 0.0
print("events", events)
print(out)
for row in table:
    print("event", *row)
