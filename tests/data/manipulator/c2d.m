pkg load control
K = tf([100 50e3 10e6 50e9],[1 81e2 20e5 21e7 21e9]);
Kd = c2d(K, 1e-4, 'tustin'); Kp = c2d(K, 1e-4, 'prewarp', 300);
w = [1 100 1000 5000 20000];
format long
for x = {Kd, Kp}
  h = squeeze(freqresp(x{1}, w));
  disp([real(h) imag(h)]);
end
G = ss(tf(1760,[1 162 8100])); Gz = c2d(G, 1e-4, 'zoh');
h = squeeze(freqresp(Gz, w)); disp([real(h) imag(h)]);
