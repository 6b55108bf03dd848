<?xml version="1.0"?>
<WindowElement><FileType>BSDF</FileType><Optical></Optical></WindowElement>
