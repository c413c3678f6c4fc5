<?xml version="1.0"?>
<!-- Written by tools/make_fg_aircraft.py from assets/hexarotor.ac and vehicles/hexa.yaml:
     edit those and rerun it. Frames: docs/flightgear.md. -->
<PropertyList>
  <path>hexarotor.ac</path>
  <!-- an FLU model, read by SimGear as (x, -z, y): back to FLU, then to aft-right-up -->
  <offsets>
    <roll-deg>-90</roll-deg>
    <heading-deg>180</heading-deg>
  </offsets>
  <!-- channel 0, ccw seen from above -->
  <animation>
    <type>spin</type>
    <object-name>rotor1</object-name>
    <property>/engines/engine[0]/rpm</property>
    <factor>1</factor>
    <center><x-m>0.238157</x-m><y-m>-0.026</y-m><z-m>-0.1375</z-m></center>
    <axis><x>0</x><y>-1</y><z>0</z></axis>
  </animation>
  <!-- channel 1, cw seen from above -->
  <animation>
    <type>spin</type>
    <object-name>rotor2</object-name>
    <property>/engines/engine[1]/rpm</property>
    <factor>-1</factor>
    <center><x-m>0.238157</x-m><y-m>-0.026</y-m><z-m>0.1375</z-m></center>
    <axis><x>0</x><y>-1</y><z>0</z></axis>
  </animation>
  <!-- channel 2, ccw seen from above -->
  <animation>
    <type>spin</type>
    <object-name>rotor3</object-name>
    <property>/engines/engine[2]/rpm</property>
    <factor>1</factor>
    <center><x-m>0</x-m><y-m>-0.026</y-m><z-m>0.275</z-m></center>
    <axis><x>0</x><y>-1</y><z>0</z></axis>
  </animation>
  <!-- channel 3, cw seen from above -->
  <animation>
    <type>spin</type>
    <object-name>rotor4</object-name>
    <property>/engines/engine[3]/rpm</property>
    <factor>-1</factor>
    <center><x-m>-0.238157</x-m><y-m>-0.026</y-m><z-m>0.1375</z-m></center>
    <axis><x>0</x><y>-1</y><z>0</z></axis>
  </animation>
  <!-- channel 4, ccw seen from above; the packet has four rpm: rotor1's, the same spin -->
  <animation>
    <type>spin</type>
    <object-name>rotor5</object-name>
    <property>/engines/engine[0]/rpm</property>
    <factor>1</factor>
    <center><x-m>-0.238157</x-m><y-m>-0.026</y-m><z-m>-0.1375</z-m></center>
    <axis><x>0</x><y>-1</y><z>0</z></axis>
  </animation>
  <!-- channel 5, cw seen from above; the packet has four rpm: rotor2's, the same spin -->
  <animation>
    <type>spin</type>
    <object-name>rotor6</object-name>
    <property>/engines/engine[1]/rpm</property>
    <factor>-1</factor>
    <center><x-m>0</x-m><y-m>-0.026</y-m><z-m>-0.275</z-m></center>
    <axis><x>0</x><y>-1</y><z>0</z></axis>
  </animation>
</PropertyList>
