<?xml version="1.0" encoding="utf-8"?>
<!-- Plastics in Mitsuba 0.6 syntax: colours given as <srgb> (numbers and #rrggbb) and an HTML
     <rgb>, a smooth and a rough plastic (nonlinear), a stratified sampler with its 0.6
     `dimension`, volpath_simple. -->
<scene version="0.6.0">
	<integrator type="volpath_simple">
		<integer name="maxDepth" value="5"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="toWorld">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="stratified">
			<integer name="sampleCount" value="4"/>
			<integer name="dimension" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="plastic">
			<srgb name="diffuseReflectance" value="#ba8d5c"/>
			<float name="intIOR" value="1.5"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="roughplastic">
			<string name="distribution" value="beckmann"/>
			<float name="alpha" value="0.15"/>
			<srgb name="diffuseReflectance" value="0.2, 0.4, 0.8"/>
			<rgb name="specularReflectance" value="#ffffff"/>
			<boolean name="nonlinear" value="true"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<srgb name="reflectance" value="0.6"/>
		</bsdf>
	</shape>

	<emitter type="point">
		<point name="position" x="-1" y="3" z="2"/>
		<rgb name="intensity" value="8, 8, 8"/>
	</emitter>
</scene>
