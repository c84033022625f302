pkg load control
wn=90; z=0.9; g=1760;
Am=[0 1; -wn^2 -2*z*wn]; Bp=[0; g];
% generalized plant: inputs [w1(2); w2; u], outputs [z1; z2; y], y = -(e) + Wn w2
W1 = tf(0.05*[1 1000],[1 0.01]); W2 = tf(5*[1 500],[1 50000]);
Ge = ss(Am, [0.001*eye(2) zeros(2,1) Bp], [1 0], zeros(1,4));
% e output of error states
[a1,b1,c1,d1]=ssdata(ss(W1)); [a2,b2,c2,d2]=ssdata(ss(W2));
A=blkdiag(Am,a1,a2);
% states: xe(2), xw1, xw2
A(3,1:2)=b1*[1 0];
B=zeros(4,4); B(1:2,1:2)=0.001*eye(2); B(1:2,4)=Bp; B(4,4)=b2;
C=zeros(3,4); D=zeros(3,4);
C(1,1:2)=d1*[1 0]; C(1,3)=c1;
C(2,4)=c2; D(2,4)=d2;
C(3,1:2)=-[1 0]; D(3,3)=0.001;
P=ss(A,B,C,D);
[K,CL,gam]=hinfsyn(P,1,1);
gam
pole(K)
zero(K)
dcgain(K)
max(real(pole(CL)))
norm(CL,inf)
Kp = tf([100 50e3 10e6 50e9],[1 81e2 20e5 21e7 21e9]);
CLp = lft(P, ss(Kp));
max(real(pole(CLp)))
norm(CLp,inf)
pole(Kp)
