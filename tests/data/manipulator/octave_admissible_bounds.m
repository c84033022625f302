pkg load control
Ts=1e-4; wn=90; z=0.9;
Ks = {tf([100 50e3 10e6 50e9],[1 81e2 20e5 21e7 21e9]), tf([100 50e3 10e6 50e9],[1 81e2 19e5 20e7 20e9]), tf([100 50e3 10e6 50e9],[1 78e2 17e5 15e7 15e9])};
ax = {[-6.4 -523 5 100 0.04], [-5.1 -534.5 5 100 0.04], [-3.3 -366.8 6.8 100 0.055]};
wf = 2*pi*2000;
function s = st(L, disc)
  if disc, s = all(abs(pole(feedback(L,1)))<1); else s = all(real(pole(feedback(L,1)))<0); end
end
function g = bis(f, lo, hi, up)
  for it=1:50
    mid=(lo+hi)/2; if f(mid)==up, lo=mid; else hi=mid; end
  end
  g=lo;
end
for a=1:3
  p = ax{a}; P0 = tf(1,[1 p(1) p(2)]);
  C = tf(p(3)) + tf(p(4),[1 0]) + tf([p(5)*wf 0],[1 wf]);
  Cu = tf([p(5) p(3) p(4)],[1 0]);
  Ge0 = tf(1,[1 2*z*wn wn^2]);
  K = Ks{a};
  fc = @(g) st(g*P0*C, 0);
  fcu = @(g) st(g*P0*Cu, 0);
  fdt = @(g) st(c2d(g*P0,Ts,'zoh')*c2d(C,Ts,'tustin'), 1);
  fdtd = @(g) st(c2d(g*P0,Ts,'zoh')*c2d(C,Ts,'tustin')*tf(1,[1 0],Ts), 1);
  ft = @(g) st(c2d(g*P0*C,Ts,'tustin'), 1);
  printf('axis %d PID lower: unfilt %.2f cont %.2f zoh+tustin %.2f +delay %.2f alltustin %.2f\n', a, bis(fcu,2000,100,1), bis(fc,2000,100,1), bis(fdt,2000,100,1), bis(fdtd,2000,100,1), bis(ft,2000,100,1));
  hc = @(g) st(g*Ge0*K, 0);
  hdt = @(g) st(c2d(g*Ge0,Ts,'zoh')*c2d(K,Ts,'tustin'), 1);
  hdtd = @(g) st(c2d(g*Ge0,Ts,'zoh')*c2d(K,Ts,'tustin')*tf(1,[1 0],Ts), 1);
  ht = @(g) st(c2d(g*Ge0*K,Ts,'tustin'), 1);
  printf('axis %d eq16 upper: cont %.2f zoh+tustin %.2f +delay %.2f alltustin %.2f\n', a, bis(hc,1000,8000,1), bis(hdt,1000,8000,1), bis(hdtd,1000,8000,1), bis(ht,1000,8000,1));
end
